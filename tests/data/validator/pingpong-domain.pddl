; Two events that re-enable each other at the same instant ("ping" then "pong"
; then "ping" again), and an event that does not falsify its own precondition.
(define (domain pingpong)
  (:requirements :fluents :negative-preconditions)
  (:predicates (ping) (pong) (stuck) (noted) (done))
  (:action serve
    :parameters ()
    :precondition (not (ping))
    :effect (ping))
  (:action jam
    :parameters ()
    :precondition (not (stuck))
    :effect (stuck))
  (:event hit-ping
    :parameters ()
    :precondition (ping)
    :effect (and (not (ping)) (pong)))
  (:event hit-pong
    :parameters ()
    :precondition (pong)
    :effect (and (not (pong)) (ping)))
  (:event note
    :parameters ()
    :precondition (stuck)
    :effect (noted))
  (:action finish
    :parameters ()
    :precondition ()
    :effect (done)))
