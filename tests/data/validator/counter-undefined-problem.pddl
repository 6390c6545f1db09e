; (c) is never given a value
(define (problem counter-undefined)
  (:domain counter)
  (:init)
  (:goal (done)))
