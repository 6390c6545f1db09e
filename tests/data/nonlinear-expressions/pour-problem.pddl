(define (problem pour-1)
  (:domain pour)
  (:init (= (level) 6) (= (total) 0))
  (:goal (>= (total) 8.5)))
