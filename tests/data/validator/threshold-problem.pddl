(define (problem threshold-1)
  (:domain threshold)
  (:init (= (level) 0) (= (basin) 0))
  (:goal (inspected)))
