base: ../paper/scenario.yaml
