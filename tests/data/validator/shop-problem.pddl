(define (problem shop-1)
  (:domain shop)
  (:init (at 5 (open)) (= (stock) 0))
  (:goal (and (sold) (stocked) (>= (stock) 3))))
