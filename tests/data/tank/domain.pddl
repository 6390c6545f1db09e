; A tank for casplan's own tests (no benchmark suite needed): an open valve
; starts the process that fills the tank; an event raises the alarm once the
; level passes 8; the durative action stirs while the valve stays open.
; Actions, then processes, then events: the order unified-planning reads.
(define (domain tank)
  (:requirements :typing :fluents :time :durative-actions :negative-preconditions)
  (:predicates (open) (alarm) (stirred))
  (:functions (level) (inflow))

  (:action open-valve
    :parameters ()
    :precondition (not (open))
    :effect (open))

  (:action close-valve
    :parameters ()
    :precondition (open)
    :effect (not (open)))

  (:durative-action stir
    :parameters ()
    :duration (= ?duration 2)
    :condition (over all (open))
    :effect (at end (stirred)))

  (:process fill
    :parameters ()
    :precondition (open)
    :effect (increase (level) (* #t (inflow))))

  (:event high
    :parameters ()
    :precondition (and (not (alarm)) (>= (level) 8))
    :effect (alarm)))
