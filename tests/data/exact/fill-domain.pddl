; A plan that ends by waiting: once the tap is open the level rises at 1 per
; unit of time, and the event full fires when it reaches 5; the goal holds
; only after that, with nothing left for the plan to do.
(define (domain fill)
  (:requirements :fluents :time :negative-preconditions)
  (:predicates (filling) (full))
  (:functions (level))
  (:action open
    :parameters ()
    :precondition (not (filling))
    :effect (filling))
  (:process flow
    :parameters ()
    :precondition (filling)
    :effect (increase (level) (* #t 1)))
  (:event full
    :parameters ()
    :precondition (and (filling) (not (full)) (>= (level) 5))
    :effect (full)))
