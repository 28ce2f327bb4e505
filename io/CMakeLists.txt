# io: see its issue
