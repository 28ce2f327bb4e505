# analysis: see its issue
