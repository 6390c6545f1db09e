(define (problem catch-1)
  (:domain catch)
  (:init (= (x) 0) (= (y) 2.6) (= (speed) 2))
  (:goal (caught)))
