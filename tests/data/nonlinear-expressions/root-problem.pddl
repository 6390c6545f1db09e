(define (problem root-1)
  (:domain root)
  (:init (= (level) 6) (= (clock) 0))
  (:goal (lit)))
