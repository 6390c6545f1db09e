(define (problem follow) (:domain follow)
  (:init (= (x) 0) (= (y) 0) (= (level) 10) (= (refilled) 0))
  (:goal (>= (y) 1)))
