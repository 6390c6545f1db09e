; A process that starts by continuous change, where another one's flow reaches
; its bound (follow, non-strict: from x = 2 on), and one whose strict condition
; sits on its bound at a happening and holds right after it (refill: the tank
; is full until drain, started by open, lowers it).
(define (domain follow)
  (:requirements :fluents :time :negative-preconditions)
  (:predicates (opened))
  (:functions (x) (y) (level) (refilled))
  (:process grow :parameters () :precondition (< (x) 2) :effect (increase (x) (* #t 1)))
  (:process follow :parameters () :precondition (>= (x) 2) :effect (increase (y) (* #t 1)))
  (:action open :parameters () :precondition (not (opened)) :effect (opened))
  (:process drain :parameters () :precondition (opened) :effect (decrease (level) (* #t 2)))
  (:process refill :parameters () :precondition (< (level) 10)
    :effect (and (increase (level) (* #t 1)) (increase (refilled) (* #t 1))))
)
