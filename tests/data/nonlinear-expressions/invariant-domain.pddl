; The rover of crossing-domain.pddl, with an invariant (ENHSP's :constraint,
; which VAL does not read) instead of the crash: x^2 >= 1 holds at both ends
; of a drive from -3 to 4 and fails in between.
(define (domain crossing-invariant)
  (:requirements :fluents :time :negative-preconditions)
  (:predicates (driving) (crashed) (jumped))
  (:functions (x))
  (:action go
    :parameters ()
    :precondition (and (not (driving)) (not (crashed)))
    :effect (driving))
  (:action halt
    :parameters ()
    :precondition (driving)
    :effect (not (driving)))
  (:action jump
    :parameters ()
    :precondition (and (not (jumped)) (not (driving)) (<= (x) -2))
    :effect (and (jumped) (assign (x) (/ (* (x) (x)) 3))))
  (:process drive
    :parameters ()
    :precondition (and (driving) (not (crashed)))
    :effect (increase (x) (* #t 1)))
  (:constraint outside
    :parameters ()
    :condition (>= (* (x) (x)) 1)))
