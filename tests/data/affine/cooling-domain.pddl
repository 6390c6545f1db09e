; A room that warms towards its heater's set point at a rate set by its fan:
; temp' = fan * (setpoint - temp), the fan and the set point changed by
; actions only (Newton's law of cooling, as in the hvac benchmark).
(define (domain cooling)
(:requirements :fluents :time :negative-preconditions)
(:predicates (on) (reported))
(:functions (temp) (setpoint) (fan) (clock))
(:process clock :parameters () :precondition ()
 :effect (increase (clock) (* #t 1)))
(:process exchange :parameters () :precondition ()
 :effect (increase (temp) (* #t (* (fan) (- (setpoint) (temp))))))
(:action heat :parameters () :precondition (not (on))
 :effect (and (on) (assign (setpoint) 30)))
(:action fan_up :parameters () :precondition (and (on) (<= (fan) 0.5))
 :effect (increase (fan) 0.5))
(:action report :parameters ()
 :precondition (and (= (clock) 3) (>= (temp) 26) (<= (temp) 28))
 :effect (reported)))
