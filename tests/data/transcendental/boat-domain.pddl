; A boat sails at speed v along its heading theta: x' = v cos(theta),
; y' = v sin(theta). It turns at a constant rate while a helm is over, so
; theta changes linearly within a step and the position follows sin and cos
; of a changing argument.
(define (domain boat)
(:requirements :fluents :time :negative-preconditions)
(:predicates (sailing) (turning) (moored))
(:functions (x) (y) (theta) (v) (turn_rate))
(:process sail :parameters () :precondition (sailing)
 :effect (and (increase (x) (* #t (* (v) (cos (theta)))))
              (increase (y) (* #t (* (v) (sin (theta)))))))
(:process turn :parameters () :precondition (and (sailing) (turning))
 :effect (increase (theta) (* #t (turn_rate))))
(:action helm_over :parameters () :precondition (and (sailing) (not (turning)))
 :effect (turning))
(:action helm_amidships :parameters () :precondition (turning)
 :effect (not (turning)))
(:action moor :parameters ()
 :precondition (and (sailing) (not (turning)) (>= (y) 8) (<= (y) 12) (>= (x) 8) (<= (x) 12))
 :effect (and (not (sailing)) (moored))))
