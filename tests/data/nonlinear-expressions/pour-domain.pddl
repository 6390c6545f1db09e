; A pour lasts at most level^2 / 4 (a non-linear duration bound over the
; state at its start); its end raises the total by its duration (?duration
; in an at-end effect).
(define (domain pour)
  (:requirements :fluents :durative-actions :duration-inequalities)
  (:predicates (done))
  (:functions (level) (total))
  (:durative-action pour
    :parameters ()
    :duration (<= ?duration (/ (* (level) (level)) 4))
    :condition (at start (not (done)))
    :effect (and (at start (done)) (at end (increase (total) ?duration)))))
