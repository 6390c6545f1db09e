(define (problem follow-refill) (:domain follow)
  (:init (= (x) 2) (= (y) 0) (= (level) 10) (= (refilled) 0))
  (:goal (>= (refilled) 1)))
