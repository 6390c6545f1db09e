; The level approaches 4; 3 is reached at clock = 2 ln 4 = 2.77.
(define (problem decay1) (:domain decay)
(:init (= (level) 0) (= (clock) 0))
(:goal (closed)))
