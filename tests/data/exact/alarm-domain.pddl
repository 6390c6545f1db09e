; Events enabled in the initial state fire at time 0, before the plan's first
; happening: ring (x >= 0 at x = 0) under both semantics; crash (gap > 0 at
; gap = 0) only within VAL's slack, and then the door may not be opened.
; (widen makes gap a fluent that plans change, so that the comparison is not
; decided once for all when the task is grounded.)
(define (domain alarm)
  (:requirements :fluents :time :negative-preconditions)
  (:predicates (armed) (rang) (crashed) (opened))
  (:functions (x) (gap))
  (:event ring
    :parameters ()
    :precondition (and (armed) (not (rang)) (>= (x) 0))
    :effect (and (rang)))
  (:event crash
    :parameters ()
    :precondition (and (not (crashed)) (> (gap) 0))
    :effect (and (crashed)))
  (:action open
    :parameters ()
    :precondition (and (rang) (not (crashed)) (not (opened)))
    :effect (and (opened)))
  (:action widen
    :parameters ()
    :precondition (opened)
    :effect (and (increase (gap) 1))))
