"""clinic_app.reports"""
