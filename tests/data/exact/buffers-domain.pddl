; Two events enabled in the initial state that change two instances of a
; function (queue) which a process compares: under exact semantics both fire
; at time 0, together. (VAL, which considers one instance only after such a
; happening, refuses every plan here anyway: events are enabled at time 0.)
(define (domain buffers)
  (:requirements :typing :fluents :time :negative-preconditions)
  (:types buffer)
  (:constants a b - buffer)
  (:predicates (full ?b - buffer) (done))
  (:functions (queue ?b - buffer))
  (:event release
    :parameters (?b - buffer)
    :precondition (and (full ?b))
    :effect (and (not (full ?b)) (increase (queue ?b) 5)))
  (:process drain
    :parameters (?b - buffer)
    :precondition (and (> (queue ?b) 0))
    :effect (and (decrease (queue ?b) (* #t 1))))
  (:action finish
    :parameters ()
    :precondition (and (not (done)) (<= (queue a) 4) (<= (queue b) 4))
    :effect (and (done))))
