; Heading east at first; the mooring lies to the north-east, about a quarter
; circle of radius v / turn_rate = 10 away.
(define (problem boat1) (:domain boat)
(:init (sailing) (= (x) 0) (= (y) 0) (= (theta) 0) (= (v) 2) (= (turn_rate) 0.2))
(:goal (moored)))
