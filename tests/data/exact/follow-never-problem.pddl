; x stops at 2 (grow needs x < 2), and y > 2 never holds: no plan
(define (problem follow-never) (:domain follow)
  (:init (= (x) 0) (= (y) 0) (= (level) 10) (= (refilled) 0))
  (:goal (and (>= (refilled) 1) (> (x) 2))))
