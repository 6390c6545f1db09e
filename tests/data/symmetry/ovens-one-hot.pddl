; o2 is to be heated, switched off again, and o1 never heated (a process and
; a numeric goal)
(define (problem ovens-one-hot) (:domain ovens)
  (:objects o1 o2 - oven)
  (:init (= (heat o1) 0) (= (heat o2) 0))
  (:goal (and (>= (heat o2) 2) (not (on o2)) (<= (heat o1) 0))))
