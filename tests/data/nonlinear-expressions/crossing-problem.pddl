(define (problem crossing-1)
  (:domain crossing)
  (:init (= (x) -3))
  (:goal (and (not (crashed)) (not (driving)) (>= (x) 4))))
