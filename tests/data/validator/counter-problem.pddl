(define (problem counter-1)
  (:domain counter)
  (:init (= (c) 0))
  (:goal (done)))
