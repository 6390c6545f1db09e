; A ball thrown up at 4 m/s under gravity 1 m/s^2: h = 4t - t^2/2 peaks at 8
; (t = 4). "watch" requires h <= 5 over all, which holds at both of its ends
; (h(0) = 0, h(10) = -10) but not in between (from t = 4 - sqrt 6).
(define (domain ball)
  (:requirements :fluents :durative-actions :time)
  (:predicates (thrown) (watched))
  (:functions (h) (v))
  (:action throw
    :parameters ()
    :precondition (not (thrown))
    :effect (and (thrown) (assign (v) 4)))
  (:process fly
    :parameters ()
    :precondition (thrown)
    :effect (and (increase (h) (* #t (v))) (decrease (v) (* #t 1))))
  (:durative-action watch
    :parameters ()
    :duration (= ?duration 10)
    :condition (over all (<= (h) 5))
    :effect (at end (watched))))
