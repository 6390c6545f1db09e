; a and b are interchangeable (the disjunction is the same set of disjuncts
; after the swap); c is not, as the goal does not mention it
(define (problem blocks-either) (:domain bw)
  (:objects a b c - block)
  (:init (ontable a) (ontable b) (ontable c) (clear a) (clear b) (clear c) (handempty))
  (:goal (and (handempty) (or (on a b) (on b a)))))
