; Seven heaters warm a room; the ice melts at a rate that reads the
; temperature, which any set of the heaters may be changing: more sources
; than a context per set of them allows (casplan/encode/flows.py), so the
; melt is one switched context, discretised.
(define (domain heaters)
  (:requirements :typing :fluents :time :negative-preconditions)
  (:types heater)
  (:predicates (on ?h - heater) (melting) (finished))
  (:functions (temp) (ice))
  (:action switch-on
    :parameters (?h - heater)
    :precondition (not (on ?h))
    :effect (on ?h))
  (:process heat
    :parameters (?h - heater)
    :precondition (on ?h)
    :effect (increase (temp) (* #t 1)))
  (:action start-melt
    :parameters ()
    :precondition (not (melting))
    :effect (melting))
  (:process melt
    :parameters ()
    :precondition (melting)
    :effect (decrease (ice) (* #t (temp))))
  (:action finish
    :parameters ()
    :precondition (and (melting) (<= (ice) 0))
    :effect (finished)))
