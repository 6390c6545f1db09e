; An event that the passing of time enables just at a happening: the bell
; rings when the clock reaches 5, and answering needs the ring. Under exact
; semantics (ENHSP's order: the events after the wait, then the actions) the
; bell rings before an answer at 5; VAL fires it after the happening at 5.
(define (domain timer)
  (:requirements :fluents :time :negative-preconditions)
  (:predicates (rang) (answered))
  (:functions (clock))
  (:process tick
    :parameters ()
    :precondition (not (rang))
    :effect (increase (clock) (* #t 1)))
  (:event ring
    :parameters ()
    :precondition (and (not (rang)) (>= (clock) 5))
    :effect (rang))
  (:action answer
    :parameters ()
    :precondition (and (rang) (not (answered)))
    :effect (answered)))
