; The goal holds in the initial state, where ring is enabled: under VAL's
; reading only the empty plan is valid (nothing fires without a happening).
(define (problem alarm-2)
  (:domain alarm)
  (:init (armed) (opened) (= (x) 0) (= (gap) 0))
  (:goal (opened)))
