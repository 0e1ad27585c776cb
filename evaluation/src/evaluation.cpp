// placeholder translation unit until the evaluator lands
