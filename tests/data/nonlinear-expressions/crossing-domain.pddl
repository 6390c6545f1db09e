; A rover drives along x from -3; the event crash fires where x^2 <= 1: at
; both ends of a drive from -3 to 4 the condition is false, and it is
; crossed in between. The only plan jumps over the hole first
; (x := x * x / 3 takes -3 to 3, a non-linear effect) and then drives on.
(define (domain crossing)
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
  (:event crash
    :parameters ()
    :precondition (and (not (crashed)) (<= (* (x) (x)) 1))
    :effect (crashed)))
