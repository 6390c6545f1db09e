(define (problem timer-1)
  (:domain timer)
  (:init (= (clock) 0))
  (:goal (answered)))
