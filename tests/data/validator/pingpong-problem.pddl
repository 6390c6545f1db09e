(define (problem pingpong-1)
  (:domain pingpong)
  (:init)
  (:goal (done)))
