; issue 12: b must be picked up first, so a and b are not interchangeable
(define (problem blocks-handempty) (:domain bw)
  (:objects a b - block)
  (:init (ontable a) (ontable b) (clear a) (clear b) (handempty))
  (:goal (and (on b a) (handempty))))
