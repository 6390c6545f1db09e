; A pendulum released from an angle: angle' = omega, omega' = -(g/l) sin(angle).
; The rate of omega depends on angle, whose rate depends on omega: no closed
; form, so the flow is discretised, with sin evaluated at every sub-step.
(define (domain pendulum)
(:requirements :fluents :time :negative-preconditions)
(:predicates (swinging) (caught))
(:functions (angle) (omega))
(:process swing :parameters () :precondition (swinging)
 :effect (and (increase (angle) (* #t (omega)))
              (decrease (omega) (* #t (* 4 (sin (angle)))))))
(:action release :parameters () :precondition (and (not (swinging)) (not (caught)))
 :effect (swinging))
(:action catch :parameters () :precondition (and (swinging) (<= (angle) -0.5))
 :effect (and (not (swinging)) (caught))))
