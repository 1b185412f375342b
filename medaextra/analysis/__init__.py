"""What a trace shows: footfalls from the measured foot forces and the gait metrics of a contact
sequence (event phases, locking, convergence, gait class, recovery), and what one walk shows in numbers
(runs)."""
