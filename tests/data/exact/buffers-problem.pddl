(define (problem buffers-1)
  (:domain buffers)
  (:init (full a) (full b) (= (queue a) 0) (= (queue b) 0))
  (:goal (done)))
