; A tank fills at a rate that decays with the time since its valve opened:
; level' = 2 exp(-0.5 clock), clock' = 1.
(define (domain decay)
(:requirements :fluents :time :negative-preconditions)
(:predicates (open) (closed))
(:functions (level) (clock))
(:process fill :parameters () :precondition (open)
 :effect (and (increase (level) (* #t (* 2 (exp (* -0.5 (clock))))))
              (increase (clock) (* #t 1))))
(:action open_valve :parameters () :precondition (and (not (open)) (not (closed)))
 :effect (open))
(:action close_valve :parameters () :precondition (and (open) (>= (level) 3))
 :effect (and (not (open)) (closed))))
