%YAML:1.0
---
!A A:d
-d
-