; With the fan at 0.5 throughout, temp(3) = 30 - 20 e^-1.5 = 25.5; at 1
; throughout 29.0: the fan goes up once, between clock 1.39 and 2.78.
(define (problem cooling1) (:domain cooling)
(:init (= (temp) 10) (= (setpoint) 10) (= (fan) 0.5) (= (clock) 0))
(:goal (reported)))
