; A tank fills at 2 units per second once opened; above 10 units an overflow
; process drains into a basin at 1 unit per second; an alarm event fires when
; the level reaches 7.
(define (domain threshold)
  (:requirements :fluents :time :negative-preconditions)
  (:predicates (open) (alarmed) (inspected))
  (:functions (level) (basin))
  (:action open-valve
    :parameters ()
    :precondition (not (open))
    :effect (open))
  (:process fill
    :parameters ()
    :precondition (open)
    :effect (increase (level) (* #t 2)))
  (:process overflow
    :parameters ()
    :precondition (> (level) 10)
    :effect (increase (basin) (* #t 1)))
  (:event alarm
    :parameters ()
    :precondition (and (>= (level) 7) (not (alarmed)))
    :effect (alarmed))
  (:action inspect
    :parameters ()
    :precondition (and (alarmed) (>= (basin) 4.9) (<= (basin) 5.1))
    :effect (inspected)))
