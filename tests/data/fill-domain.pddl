; A tank must hold 15 units when a 12-unit window closes, and a pump adds 1
; unit per unit of time for at most 10: only two pumps running at once can
; do it (copies of one durative action that overlap).
(define (domain fill)
(:requirements :typing :fluents :durative-actions :duration-inequalities :negative-preconditions)
(:predicates (open) (used) (done))
(:functions (level))
(:durative-action window
 :parameters ()
 :duration (= ?duration 12)
 :condition (and (at start (not (used))) (at end (>= (level) 15)))
 :effect (and (at start (open)) (at start (used)) (at end (not (open))) (at end (done))))
(:durative-action pump
 :parameters ()
 :duration (<= ?duration 10)
 :condition (over all (open))
 :effect (increase (level) (* #t 1))))
