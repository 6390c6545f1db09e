; Not for VAL, which reads no sqrt or sin: a lamp may be switched on while
; the square root of a draining level is still above 2 and the sine of a
; clock has passed 1/2, conditions only a numerical method decides.
(define (domain root)
  (:requirements :fluents :time :negative-preconditions)
  (:predicates (running) (lit))
  (:functions (level) (clock))
  (:action begin-run
    :parameters ()
    :precondition (not (running))
    :effect (running))
  (:process run
    :parameters ()
    :precondition (running)
    :effect (and (decrease (level) (* #t 1)) (increase (clock) (* #t 0.5))))
  (:action light
    :parameters ()
    :precondition (and (running) (>= (sqrt (level)) 2) (>= (sin (clock)) 0.5))
    :effect (lit)))
