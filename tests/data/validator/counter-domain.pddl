; Counters for the interference rules: "bump" and "bump-also" only increase
; (c) and commute; "read-and-bump" reads (c) in its precondition; "reset"
; assigns it.
(define (domain counter)
  (:requirements :fluents)
  (:predicates (done))
  (:functions (c))
  (:action bump
    :parameters ()
    :precondition ()
    :effect (increase (c) 1))
  (:action bump-also
    :parameters ()
    :precondition ()
    :effect (increase (c) 2))
  (:action read-and-bump
    :parameters ()
    :precondition (< (c) 100)
    :effect (increase (c) 1))
  (:action reset
    :parameters ()
    :precondition ()
    :effect (assign (c) 0))
  (:action finish
    :parameters ()
    :precondition (>= (c) 3)
    :effect (done)))
