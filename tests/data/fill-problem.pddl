(define (problem fill1) (:domain fill)
(:init (= (level) 0))
(:goal (done)))
