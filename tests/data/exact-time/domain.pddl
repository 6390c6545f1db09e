; A clock that runs once started; the task can be done only when the clock
; reads exactly m/k (k x = m, both as <= and >=): a plan exists, but only with
; a time that no decimal gives exactly (m/k = 1/3 in the problems). Printed in
; decimal, k x - m misses 0 by k times the rounding error: within VAL's slack
; (1e-4) for the smaller k, beyond it for the larger.
(define (domain exact-time)
  (:requirements :typing :fluents :time)
  (:predicates (idle) (running) (done))
  (:functions (x) (k) (m))
  (:process tick
    :parameters ()
    :precondition (running)
    :effect (increase (x) (* #t 1)))
  (:action go
    :parameters ()
    :precondition (idle)
    :effect (and (running) (not (idle))))
  (:action finish
    :parameters ()
    :precondition (and (running) (>= (- (* (k) (x)) (m)) 0) (<= (- (* (k) (x)) (m)) 0))
    :effect (and (done) (not (running)))))
