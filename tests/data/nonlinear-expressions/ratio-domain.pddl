; A tank drains at a constant rate; a valve may be opened once the ratio of
; two levels, a quotient of changing fluents, has dropped to 1/2.
(define (domain ratio)
  (:requirements :fluents :time :negative-preconditions)
  (:predicates (draining) (opened))
  (:functions (a) (b))
  (:action begin-drain
    :parameters ()
    :precondition (not (draining))
    :effect (draining))
  (:process drain
    :parameters ()
    :precondition (draining)
    :effect (decrease (a) (* #t 1)))
  (:action open-valve
    :parameters ()
    :precondition (and (draining) (<= (/ (a) (b)) 0.5) (<= (/ 24 (+ (a) (b))) 1.4))
    :effect (opened)))
