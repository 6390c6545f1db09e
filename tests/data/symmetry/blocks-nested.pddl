; the goal nests conjunctions; only their conjuncts matter
(define (problem blocks-nested) (:domain bw)
  (:objects a b c - block)
  (:init (ontable a) (ontable b) (ontable c) (clear a) (clear b) (clear c) (handempty))
  (:goal (and (on b a) (and (handempty) (and (on c b))))))
