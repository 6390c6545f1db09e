(define (domain tanks)
  (:requirements :typing :numeric-fluents)
  (:types tank)
  (:functions (level ?t - tank) (capacity ?t - tank))
  (:action fill
    :parameters (?t - tank)
    :precondition (< (level ?t) (capacity ?t))
    :effect (increase (level ?t) 1)))
