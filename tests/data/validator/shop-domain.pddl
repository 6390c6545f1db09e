; A shop that opens at a timed initial literal; selling needs it open.
(define (domain shop)
  (:requirements :fluents :timed-initial-literals :durative-actions)
  (:predicates (open) (sold) (stocked))
  (:functions (stock))
  (:action sell
    :parameters ()
    :precondition (open)
    :effect (sold))
  (:durative-action restock
    :parameters ()
    :duration (= ?duration 3)
    :condition (at start (open))
    :effect (and (increase (stock) (* #t 1)) (at end (stocked)))))
