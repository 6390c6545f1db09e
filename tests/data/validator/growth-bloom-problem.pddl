(define (problem growth-bloom)
  (:domain growth)
  (:init (= (x) 1))
  (:goal (bloomed)))
