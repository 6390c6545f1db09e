; p2 goes to l3 and p1 stays at l1: neither the packages nor l2 and l3 are
; interchangeable; the two trucks are
(define (problem logistics-one-package) (:domain logistics)
  (:objects t1 t2 - truck p1 p2 - package l1 l2 l3 - location)
  (:init (at t1 l1) (at t2 l1) (at p1 l1) (at p2 l1))
  (:goal (and (at p2 l3) (at p1 l1))))
