(define (problem beyond-slack)
  (:domain exact-time)
  (:init (idle) (= (x) 0) (= (k) 3000000000) (= (m) 1000000000))
  (:goal (done)))
