; Exponential growth x' = x (not a polynomial trajectory: integrated numerically);
; the event "bloom" fires when x reaches 7, i.e. at ln 7 after the start.
(define (domain growth)
  (:requirements :fluents :time :negative-preconditions)
  (:predicates (growing) (bloomed) (picked))
  (:functions (x))
  (:action plant
    :parameters ()
    :precondition (not (growing))
    :effect (growing))
  (:process grow
    :parameters ()
    :precondition (growing)
    :effect (increase (x) (* #t (x))))
  (:event bloom
    :parameters ()
    :precondition (and (growing) (>= (x) 7) (not (bloomed)))
    :effect (bloomed))
  (:action pick
    :parameters ()
    :precondition (bloomed)
    :effect (picked)))
