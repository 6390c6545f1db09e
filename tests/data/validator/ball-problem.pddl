(define (problem ball-1)
  (:domain ball)
  (:init (= (h) 0) (= (v) 0))
  (:goal (watched)))
