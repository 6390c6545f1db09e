; issue 12: the goal's conjunction names the blocks in an order no swap keeps
(define (problem blocks-chain) (:domain bw)
  (:objects a b c - block)
  (:init (ontable a) (ontable b) (ontable c) (clear a) (clear b) (clear c) (handempty))
  (:goal (and (on a b) (on b c))))
