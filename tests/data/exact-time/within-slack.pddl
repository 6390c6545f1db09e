(define (problem within-slack)
  (:domain exact-time)
  (:init (idle) (= (x) 0) (= (k) 30000) (= (m) 10000))
  (:goal (done)))
