# apps: see its issue
