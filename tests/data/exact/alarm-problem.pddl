(define (problem alarm-1)
  (:domain alarm)
  (:init (armed) (= (x) 0) (= (gap) 0))
  (:goal (opened)))
