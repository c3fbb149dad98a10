robot: {platform: {mass: 1}}
---
robot: {platform: {mass: 2}}
...
--- 
