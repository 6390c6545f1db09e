; A net moves along x at constant speed; a ball sits at (5, 3). The net can
; catch it only within distance 1: a polynomial precondition (a disc).
(define (domain catch)
  (:requirements :fluents :time :negative-preconditions)
  (:predicates (moving) (caught))
  (:functions (x) (y) (speed))
  (:action go
    :parameters ()
    :precondition (not (moving))
    :effect (moving))
  (:process move
    :parameters ()
    :precondition (moving)
    :effect (increase (x) (* #t (speed))))
  (:action catch
    :parameters ()
    :precondition (and (moving)
                       (<= (+ (* (- (x) 5) (- (x) 5)) (* (- (y) 3) (- (y) 3))) 0.25))
    :effect (and (caught) (not (moving)))))
