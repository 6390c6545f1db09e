(define (problem strict-1)
  (:domain strict)
  (:init (= (level) 0))
  (:goal (drained)))
