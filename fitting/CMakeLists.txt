# fitting: see its issue
