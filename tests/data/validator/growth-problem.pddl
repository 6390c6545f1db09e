(define (problem growth-1)
  (:domain growth)
  (:init (= (x) 1))
  (:goal (picked)))
