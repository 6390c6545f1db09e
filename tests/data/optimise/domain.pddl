; Three ways to the office: walking (fit people only) and a taxi are one long
; action each; driving takes two short ones (fetch the car, then drive), so it
; needs more happenings, and a planner that tries the fewest happenings first
; meets the slower or dearer plans first.
(define (domain commute)
  (:requirements :typing :durative-actions :fluents)
  (:types person)
  (:predicates (at-home ?p - person) (at-office ?p - person) (has-car ?p - person)
               (fit ?p - person))
  (:functions (fuel-used))
  (:durative-action walk
    :parameters (?p - person)
    :duration (= ?duration 30)
    :condition (and (at start (at-home ?p)) (at start (fit ?p)))
    :effect (and (at start (not (at-home ?p))) (at end (at-office ?p))))
  (:durative-action taxi
    :parameters (?p - person)
    :duration (= ?duration 10)
    :condition (at start (at-home ?p))
    :effect (and (at start (not (at-home ?p))) (at end (at-office ?p))
                 (at end (increase (fuel-used) 10))))
  (:durative-action fetch-car
    :parameters (?p - person)
    :duration (= ?duration 2)
    :condition (at start (at-home ?p))
    :effect (at end (has-car ?p)))
  (:durative-action drive
    :parameters (?p - person)
    :duration (= ?duration 5)
    :condition (and (at start (has-car ?p)) (at start (at-home ?p)))
    :effect (and (at start (not (at-home ?p))) (at end (at-office ?p))
                 (at end (increase (fuel-used) 3)))))
