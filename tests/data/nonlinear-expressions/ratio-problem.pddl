(define (problem ratio-1)
  (:domain ratio)
  (:init (= (a) 10) (= (b) 12))
  (:goal (opened)))
