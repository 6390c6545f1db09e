; A strict comparison met with equality: the tank is empty, and draining needs
; a level above 0. VAL's slack makes (> (level) 0) true at level 0; exact
; semantics does not. (fill makes the level a fluent that plans change, so
; that the comparison is not decided once for all when the task is grounded.)
(define (domain strict)
  (:requirements :fluents :negative-preconditions)
  (:predicates (drained))
  (:functions (level))
  (:action drain
    :parameters ()
    :precondition (and (> (level) 0) (not (drained)))
    :effect (drained))
  (:action fill
    :parameters ()
    :precondition (not (drained))
    :effect (increase (level) 1)))
