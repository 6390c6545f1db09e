(define (problem invariant-1)
  (:domain crossing-invariant)
  (:init (= (x) -3))
  (:goal (and (not (crashed)) (not (driving)) (>= (x) 4))))
