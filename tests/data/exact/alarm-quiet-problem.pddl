; Not armed: only crash is enabled in the initial state, and only within VAL's
; slack ((> (gap) 0) at gap = 0).
(define (problem alarm-3)
  (:domain alarm)
  (:init (= (x) 0) (= (gap) 0))
  (:goal (opened)))
