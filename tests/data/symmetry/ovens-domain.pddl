(define (domain ovens)
  (:requirements :typing :fluents :time)
  (:types oven)
  (:predicates (on ?o - oven))
  (:functions (heat ?o - oven))
  (:action switch-on
    :parameters (?o - oven)
    :precondition (not (on ?o))
    :effect (on ?o))
  (:action switch-off
    :parameters (?o - oven)
    :precondition (on ?o)
    :effect (not (on ?o)))
  (:process heating
    :parameters (?o - oven)
    :precondition (on ?o)
    :effect (increase (heat ?o) (* #t 1))))
